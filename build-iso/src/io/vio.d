build-iso/src/io/vio.o: src/io/vio.c src/io/vio.h src/io/../core/err.h \
 src/io/../core/img.h src/io/../core/err.h src/io/../core/vol.h \
 src/io/../core/mat.h src/io/raw.h src/io/dcm.h src/io/img2d.h \
 src/io/mha.h src/io/nii.h src/io/npy.h src/io/rfile.h
src/io/vio.h:
src/io/../core/err.h:
src/io/../core/img.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/mat.h:
src/io/raw.h:
src/io/dcm.h:
src/io/img2d.h:
src/io/mha.h:
src/io/nii.h:
src/io/npy.h:
src/io/rfile.h:

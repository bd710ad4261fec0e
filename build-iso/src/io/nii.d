build-iso/src/io/nii.o: src/io/nii.c src/io/nii.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/../core/mat.h \
 src/io/afile.h src/io/rfile.h
src/io/nii.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/../core/mat.h:
src/io/afile.h:
src/io/rfile.h:

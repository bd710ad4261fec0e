build-iso/tests/t_nii.o: tests/t_nii.c src/core/alloc.h src/core/err.h \
 src/core/err.h src/core/mat.h src/core/vol.h src/core/mat.h src/io/nii.h \
 src/io/../core/err.h src/io/../core/vol.h tests/t.h
src/core/alloc.h:
src/core/err.h:
src/core/err.h:
src/core/mat.h:
src/core/vol.h:
src/core/mat.h:
src/io/nii.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:

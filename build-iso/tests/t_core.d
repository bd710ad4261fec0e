build-iso/tests/t_core.o: tests/t_core.c src/core/alloc.h src/core/err.h \
 src/core/err.h src/core/img.h src/core/mat.h src/core/mesh.h \
 src/core/pix.h src/core/img.h src/core/vol.h src/core/mat.h tests/t.h
src/core/alloc.h:
src/core/err.h:
src/core/err.h:
src/core/img.h:
src/core/mat.h:
src/core/mesh.h:
src/core/pix.h:
src/core/img.h:
src/core/vol.h:
src/core/mat.h:
tests/t.h:

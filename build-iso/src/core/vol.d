build-iso/src/core/vol.o: src/core/vol.c src/core/vol.h src/core/err.h \
 src/core/mat.h src/core/alloc.h
src/core/vol.h:
src/core/err.h:
src/core/mat.h:
src/core/alloc.h:

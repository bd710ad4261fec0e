build-iso/src/core/mesh.o: src/core/mesh.c src/core/mesh.h src/core/err.h \
 src/core/alloc.h
src/core/mesh.h:
src/core/err.h:
src/core/alloc.h:

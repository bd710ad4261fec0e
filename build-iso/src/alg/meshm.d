build-iso/src/alg/meshm.o: src/alg/meshm.c src/alg/meshm.h \
 src/alg/../core/err.h src/alg/../core/mesh.h src/alg/../core/err.h \
 src/alg/../core/alloc.h
src/alg/meshm.h:
src/alg/../core/err.h:
src/alg/../core/mesh.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:

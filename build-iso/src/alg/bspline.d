build-iso/src/alg/bspline.o: src/alg/bspline.c src/alg/bspline.h \
 src/alg/../core/err.h src/alg/../core/alloc.h src/alg/../core/err.h
src/alg/bspline.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:
src/alg/../core/err.h:

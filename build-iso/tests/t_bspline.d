build-iso/tests/t_bspline.o: tests/t_bspline.c src/alg/bspline.h \
 src/alg/../core/err.h src/core/alloc.h src/core/err.h tests/t.h
src/alg/bspline.h:
src/alg/../core/err.h:
src/core/alloc.h:
src/core/err.h:
tests/t.h:

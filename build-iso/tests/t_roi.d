build-iso/tests/t_roi.o: tests/t_roi.c src/alg/roi.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/bspline.h src/core/alloc.h src/core/err.h src/core/img.h \
 tests/t.h
src/alg/roi.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/bspline.h:
src/core/alloc.h:
src/core/err.h:
src/core/img.h:
tests/t.h:

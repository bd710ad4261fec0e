build-iso/src/alg/roi.o: src/alg/roi.c src/alg/roi.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/bspline.h src/alg/../core/alloc.h
src/alg/roi.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/bspline.h:
src/alg/../core/alloc.h:

build-iso/src/alg/hist.o: src/alg/hist.c src/alg/hist.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/alloc.h
src/alg/hist.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:

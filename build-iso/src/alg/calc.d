build-iso/src/alg/calc.o: src/alg/calc.c src/alg/calc.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/alloc.h src/alg/filt.h
src/alg/calc.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:
src/alg/filt.h:

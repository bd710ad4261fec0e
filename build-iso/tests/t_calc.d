build-iso/tests/t_calc.o: tests/t_calc.c src/alg/calc.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/filt.h src/core/alloc.h src/core/err.h src/core/img.h tests/t.h
src/alg/calc.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/filt.h:
src/core/alloc.h:
src/core/err.h:
src/core/img.h:
tests/t.h:

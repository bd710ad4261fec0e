build-iso/tests/t_histeq.o: tests/t_histeq.c src/alg/histeq.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 tests/t.h
src/alg/histeq.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
tests/t.h:

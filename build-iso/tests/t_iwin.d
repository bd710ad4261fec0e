build-iso/tests/t_iwin.o: tests/t_iwin.c src/alg/iwin.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/core/img.h tests/t.h
src/alg/iwin.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/core/img.h:
tests/t.h:

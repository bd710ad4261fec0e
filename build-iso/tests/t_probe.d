build-iso/tests/t_probe.o: tests/t_probe.c src/alg/hist.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/probe.h src/alg/rot.h tests/t.h
src/alg/hist.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/probe.h:
src/alg/rot.h:
tests/t.h:

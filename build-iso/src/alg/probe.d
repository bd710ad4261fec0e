build-iso/src/alg/probe.o: src/alg/probe.c src/alg/probe.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/alloc.h
src/alg/probe.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:

build-iso/src/alg/iwin.o: src/alg/iwin.c src/alg/iwin.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h
src/alg/iwin.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:

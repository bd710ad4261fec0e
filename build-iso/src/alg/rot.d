build-iso/src/alg/rot.o: src/alg/rot.c src/alg/rot.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h
src/alg/rot.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:

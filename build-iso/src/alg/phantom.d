build-iso/src/alg/phantom.o: src/alg/phantom.c src/alg/phantom.h \
 src/alg/../core/err.h src/alg/../core/vol.h src/alg/../core/err.h \
 src/alg/../core/mat.h
src/alg/phantom.h:
src/alg/../core/err.h:
src/alg/../core/vol.h:
src/alg/../core/err.h:
src/alg/../core/mat.h:

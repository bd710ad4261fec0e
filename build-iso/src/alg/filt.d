build-iso/src/alg/filt.o: src/alg/filt.c src/alg/filt.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/alloc.h
src/alg/filt.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:

build-iso/src/alg/oslice.o: src/alg/oslice.c src/alg/oslice.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/vol.h src/alg/../core/mat.h src/alg/../core/orient.h
src/alg/oslice.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/vol.h:
src/alg/../core/mat.h:
src/alg/../core/orient.h:

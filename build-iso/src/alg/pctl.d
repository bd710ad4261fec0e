build-iso/src/alg/pctl.o: src/alg/pctl.c src/alg/pctl.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/vol.h src/alg/../core/mat.h src/alg/../core/alloc.h
src/alg/pctl.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/vol.h:
src/alg/../core/mat.h:
src/alg/../core/alloc.h:

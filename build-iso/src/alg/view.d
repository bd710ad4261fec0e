build-iso/src/alg/view.o: src/alg/view.c src/alg/view.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h
src/alg/view.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:

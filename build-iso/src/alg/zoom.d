build-iso/src/alg/zoom.o: src/alg/zoom.c src/alg/zoom.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h
src/alg/zoom.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:

build-iso/src/alg/histeq.o: src/alg/histeq.c src/alg/histeq.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/alloc.h
src/alg/histeq.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/alloc.h:

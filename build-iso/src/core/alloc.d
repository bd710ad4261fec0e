build-iso/src/core/alloc.o: src/core/alloc.c src/core/alloc.h \
 src/core/err.h
src/core/alloc.h:
src/core/err.h:

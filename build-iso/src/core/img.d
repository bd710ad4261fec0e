build-iso/src/core/img.o: src/core/img.c src/core/img.h src/core/err.h \
 src/core/alloc.h
src/core/img.h:
src/core/err.h:
src/core/alloc.h:

build-iso/src/core/pix.o: src/core/pix.c src/core/pix.h src/core/err.h \
 src/core/img.h src/core/alloc.h
src/core/pix.h:
src/core/err.h:
src/core/img.h:
src/core/alloc.h:

build-iso/src/core/draw.o: src/core/draw.c src/core/draw.h src/core/pix.h \
 src/core/err.h src/core/img.h
src/core/draw.h:
src/core/pix.h:
src/core/err.h:
src/core/img.h:

build-iso/tests/t_draw.o: tests/t_draw.c src/core/draw.h src/core/pix.h \
 src/core/err.h src/core/img.h src/core/pix.h tests/t.h
src/core/draw.h:
src/core/pix.h:
src/core/err.h:
src/core/img.h:
src/core/pix.h:
tests/t.h:

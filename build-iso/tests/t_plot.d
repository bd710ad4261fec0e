build-iso/tests/t_plot.o: tests/t_plot.c src/core/pix.h src/core/err.h \
 src/core/img.h src/out/out_png.h src/out/../core/err.h \
 src/out/../core/pix.h src/out/plot.h tests/t.h
src/core/pix.h:
src/core/err.h:
src/core/img.h:
src/out/out_png.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/plot.h:
tests/t.h:

build-iso/src/out/plot.o: src/out/plot.c src/out/plot.h \
 src/out/../core/err.h src/out/../core/pix.h src/out/../core/err.h \
 src/out/../core/img.h src/out/../core/draw.h src/out/../core/pix.h
src/out/plot.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/../core/err.h:
src/out/../core/img.h:
src/out/../core/draw.h:
src/out/../core/pix.h:

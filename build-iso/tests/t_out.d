build-iso/tests/t_out.o: tests/t_out.c /usr/include/sixel/sixel.h \
 src/core/alloc.h src/core/err.h src/core/pix.h src/core/img.h \
 src/core/vol.h src/core/mat.h src/io/img2d.h src/io/../core/err.h \
 src/io/../core/vol.h src/out/out_png.h src/out/../core/err.h \
 src/out/../core/pix.h src/out/out_sixel.h tests/t.h
/usr/include/sixel/sixel.h:
src/core/alloc.h:
src/core/err.h:
src/core/pix.h:
src/core/img.h:
src/core/vol.h:
src/core/mat.h:
src/io/img2d.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/out/out_png.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/out_sixel.h:
tests/t.h:

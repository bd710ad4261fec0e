build-iso/tests/t_img2d.o: tests/t_img2d.c /usr/include/libpng16/png.h \
 /usr/include/libpng16/pnglibconf.h /usr/include/libpng16/pngconf.h \
 src/core/alloc.h src/core/err.h src/core/vol.h src/core/mat.h \
 src/io/img2d.h src/io/../core/err.h src/io/../core/vol.h tests/t.h
/usr/include/libpng16/png.h:
/usr/include/libpng16/pnglibconf.h:
/usr/include/libpng16/pngconf.h:
src/core/alloc.h:
src/core/err.h:
src/core/vol.h:
src/core/mat.h:
src/io/img2d.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:

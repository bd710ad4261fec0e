build-iso/src/io/img2d.o: src/io/img2d.c src/io/img2d.h \
 src/io/../core/err.h src/io/../core/vol.h src/io/../core/err.h \
 src/io/../core/mat.h /usr/include/libpng16/png.h \
 /usr/include/libpng16/pnglibconf.h /usr/include/libpng16/pngconf.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/rfile.h
src/io/img2d.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
/usr/include/libpng16/png.h:
/usr/include/libpng16/pnglibconf.h:
/usr/include/libpng16/pngconf.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/rfile.h:

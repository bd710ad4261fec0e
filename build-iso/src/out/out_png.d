build-iso/src/out/out_png.o: src/out/out_png.c src/out/out_png.h \
 src/out/../core/err.h src/out/../core/pix.h src/out/../core/err.h \
 src/out/../core/img.h /usr/include/libpng16/png.h \
 /usr/include/libpng16/pnglibconf.h /usr/include/libpng16/pngconf.h \
 src/out/../core/alloc.h src/out/../io/afile.h \
 src/out/../io/../core/err.h src/out/../io/rfile.h
src/out/out_png.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/../core/err.h:
src/out/../core/img.h:
/usr/include/libpng16/png.h:
/usr/include/libpng16/pnglibconf.h:
/usr/include/libpng16/pngconf.h:
src/out/../core/alloc.h:
src/out/../io/afile.h:
src/out/../io/../core/err.h:
src/out/../io/rfile.h:

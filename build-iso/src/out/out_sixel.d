build-iso/src/out/out_sixel.o: src/out/out_sixel.c src/out/out_sixel.h \
 src/out/../core/err.h src/out/../core/pix.h src/out/../core/err.h \
 src/out/../core/img.h /usr/include/sixel/sixel.h src/out/../core/alloc.h \
 src/out/../io/afile.h src/out/../io/../core/err.h
src/out/out_sixel.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/../core/err.h:
src/out/../core/img.h:
/usr/include/sixel/sixel.h:
src/out/../core/alloc.h:
src/out/../io/afile.h:
src/out/../io/../core/err.h:

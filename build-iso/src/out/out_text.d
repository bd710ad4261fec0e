build-iso/src/out/out_text.o: src/out/out_text.c src/out/out_text.h \
 src/out/../core/err.h src/out/../core/pix.h src/out/../core/err.h \
 src/out/../core/img.h src/out/../core/alloc.h
src/out/out_text.h:
src/out/../core/err.h:
src/out/../core/pix.h:
src/out/../core/err.h:
src/out/../core/img.h:
src/out/../core/alloc.h:

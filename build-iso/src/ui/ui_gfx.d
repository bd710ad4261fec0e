build-iso/src/ui/ui_gfx.o: src/ui/ui_gfx.c src/ui/../out/out_sixel.h \
 src/ui/../out/../core/err.h src/ui/../out/../core/pix.h \
 src/ui/../out/../core/err.h src/ui/../out/../core/img.h src/ui/ui.h \
 src/ui/../core/img.h src/ui/../core/pix.h src/ui/../core/vol.h \
 src/ui/../core/err.h src/ui/../core/mat.h src/ui/../out/term.h
src/ui/../out/out_sixel.h:
src/ui/../out/../core/err.h:
src/ui/../out/../core/pix.h:
src/ui/../out/../core/err.h:
src/ui/../out/../core/img.h:
src/ui/ui.h:
src/ui/../core/img.h:
src/ui/../core/pix.h:
src/ui/../core/vol.h:
src/ui/../core/err.h:
src/ui/../core/mat.h:
src/ui/../out/term.h:

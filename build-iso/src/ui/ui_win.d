build-iso/src/ui/ui_win.o: src/ui/ui_win.c src/ui/../core/alloc.h \
 src/ui/../core/err.h src/ui/ui.h src/ui/../core/img.h \
 src/ui/../core/pix.h src/ui/../core/img.h src/ui/../core/vol.h \
 src/ui/../core/mat.h src/ui/../out/term.h
src/ui/../core/alloc.h:
src/ui/../core/err.h:
src/ui/ui.h:
src/ui/../core/img.h:
src/ui/../core/pix.h:
src/ui/../core/img.h:
src/ui/../core/vol.h:
src/ui/../core/mat.h:
src/ui/../out/term.h:

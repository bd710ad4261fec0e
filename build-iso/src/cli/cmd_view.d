build-iso/src/cli/cmd_view.o: src/cli/cmd_view.c src/cli/../ui/ui.h \
 src/cli/../ui/../core/img.h src/cli/../ui/../core/err.h \
 src/cli/../ui/../core/pix.h src/cli/../ui/../core/img.h \
 src/cli/../ui/../core/vol.h src/cli/../ui/../core/mat.h \
 src/cli/../ui/../out/term.h src/cli/cli.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/vol.h src/cli/../io/vio.h \
 src/cli/../io/../core/err.h src/cli/../io/../core/img.h \
 src/cli/../io/../core/vol.h src/cli/../io/raw.h
src/cli/../ui/ui.h:
src/cli/../ui/../core/img.h:
src/cli/../ui/../core/err.h:
src/cli/../ui/../core/pix.h:
src/cli/../ui/../core/img.h:
src/cli/../ui/../core/vol.h:
src/cli/../ui/../core/mat.h:
src/cli/../ui/../out/term.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

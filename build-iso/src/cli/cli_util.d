build-iso/src/cli/cli_util.o: src/cli/cli_util.c src/cli/../core/draw.h \
 src/cli/../core/pix.h src/cli/../core/err.h src/cli/../core/img.h \
 src/cli/../core/pix.h src/cli/../io/rfile.h src/cli/../io/../core/err.h \
 src/cli/../out/out_png.h src/cli/../out/../core/err.h \
 src/cli/../out/../core/pix.h src/cli/../out/out_sixel.h src/cli/cli.h \
 src/cli/../core/err.h src/cli/../core/img.h src/cli/../core/vol.h \
 src/cli/../core/mat.h src/cli/../io/vio.h src/cli/../io/../core/img.h \
 src/cli/../io/../core/vol.h src/cli/../io/raw.h
src/cli/../core/draw.h:
src/cli/../core/pix.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/pix.h:
src/cli/../io/rfile.h:
src/cli/../io/../core/err.h:
src/cli/../out/out_png.h:
src/cli/../out/../core/err.h:
src/cli/../out/../core/pix.h:
src/cli/../out/out_sixel.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../core/mat.h:
src/cli/../io/vio.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

build-iso/src/cli/cmd_demo.o: src/cli/cmd_demo.c src/cli/../alg/oslice.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/img.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/vol.h \
 src/cli/../alg/../core/mat.h src/cli/../alg/pctl.h src/cli/../alg/zoom.h \
 src/cli/../core/draw.h src/cli/../core/pix.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/orient.h src/cli/../core/mat.h \
 src/cli/../core/pix.h src/cli/../out/out_sixel.h \
 src/cli/../out/../core/err.h src/cli/../out/../core/pix.h \
 src/cli/../out/out_text.h src/cli/../out/term.h src/cli/cli.h \
 src/cli/../core/err.h src/cli/../core/img.h src/cli/../core/vol.h \
 src/cli/../io/vio.h src/cli/../io/../core/err.h \
 src/cli/../io/../core/img.h src/cli/../io/../core/vol.h \
 src/cli/../io/raw.h
src/cli/../alg/oslice.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/img.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/vol.h:
src/cli/../alg/../core/mat.h:
src/cli/../alg/pctl.h:
src/cli/../alg/zoom.h:
src/cli/../core/draw.h:
src/cli/../core/pix.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/orient.h:
src/cli/../core/mat.h:
src/cli/../core/pix.h:
src/cli/../out/out_sixel.h:
src/cli/../out/../core/err.h:
src/cli/../out/../core/pix.h:
src/cli/../out/out_text.h:
src/cli/../out/term.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

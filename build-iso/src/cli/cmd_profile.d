build-iso/src/cli/cmd_profile.o: src/cli/cmd_profile.c \
 src/cli/../alg/probe.h src/cli/../alg/../core/err.h \
 src/cli/../alg/../core/img.h src/cli/../alg/../core/err.h \
 src/cli/../core/pix.h src/cli/../core/err.h src/cli/../core/img.h \
 src/cli/../io/rfile.h src/cli/../io/../core/err.h \
 src/cli/../out/out_png.h src/cli/../out/../core/err.h \
 src/cli/../out/../core/pix.h src/cli/../out/out_sixel.h \
 src/cli/../out/plot.h src/cli/cli.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/vol.h src/cli/../core/mat.h \
 src/cli/../io/vio.h src/cli/../io/../core/img.h \
 src/cli/../io/../core/vol.h src/cli/../io/raw.h
src/cli/../alg/probe.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/img.h:
src/cli/../alg/../core/err.h:
src/cli/../core/pix.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../io/rfile.h:
src/cli/../io/../core/err.h:
src/cli/../out/out_png.h:
src/cli/../out/../core/err.h:
src/cli/../out/../core/pix.h:
src/cli/../out/out_sixel.h:
src/cli/../out/plot.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../core/mat.h:
src/cli/../io/vio.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

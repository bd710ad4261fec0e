build-iso/src/cli/cmd_zoom.o: src/cli/cmd_zoom.c src/cli/../alg/pctl.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/img.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/vol.h \
 src/cli/../alg/../core/mat.h src/cli/../alg/zoom.h src/cli/cli.h \
 src/cli/../core/err.h src/cli/../core/img.h src/cli/../core/vol.h \
 src/cli/../io/vio.h src/cli/../io/../core/err.h \
 src/cli/../io/../core/img.h src/cli/../io/../core/vol.h \
 src/cli/../io/raw.h
src/cli/../alg/pctl.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/img.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/vol.h:
src/cli/../alg/../core/mat.h:
src/cli/../alg/zoom.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

build-iso/src/cli/cmd_window.o: src/cli/cmd_window.c \
 src/cli/../alg/iwin.h src/cli/../alg/../core/err.h \
 src/cli/../alg/../core/img.h src/cli/../alg/../core/err.h src/cli/cli.h \
 src/cli/../core/err.h src/cli/../core/img.h src/cli/../core/vol.h \
 src/cli/../core/err.h src/cli/../core/mat.h src/cli/../io/vio.h \
 src/cli/../io/../core/err.h src/cli/../io/../core/img.h \
 src/cli/../io/../core/vol.h src/cli/../io/raw.h
src/cli/../alg/iwin.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/img.h:
src/cli/../alg/../core/err.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../core/err.h:
src/cli/../core/mat.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

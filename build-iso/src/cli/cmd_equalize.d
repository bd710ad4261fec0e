build-iso/src/cli/cmd_equalize.o: src/cli/cmd_equalize.c \
 src/cli/../alg/histeq.h src/cli/../alg/../core/err.h \
 src/cli/../alg/../core/img.h src/cli/../alg/../core/err.h src/cli/cli.h \
 src/cli/../core/err.h src/cli/../core/img.h src/cli/../core/vol.h \
 src/cli/../core/err.h src/cli/../core/mat.h src/cli/../io/vio.h \
 src/cli/../io/../core/err.h src/cli/../io/../core/img.h \
 src/cli/../io/../core/vol.h src/cli/../io/raw.h
src/cli/../alg/histeq.h:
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

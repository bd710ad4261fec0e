build-iso/src/cli/main.o: src/cli/main.c src/cli/../core/alloc.h \
 src/cli/../core/err.h src/cli/cli.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/vol.h src/cli/../core/mat.h \
 src/cli/../io/vio.h src/cli/../io/../core/err.h \
 src/cli/../io/../core/img.h src/cli/../io/../core/vol.h \
 src/cli/../io/raw.h build-iso/cli/cli_cmds.inc
src/cli/../core/alloc.h:
src/cli/../core/err.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../core/mat.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:
build-iso/cli/cli_cmds.inc:

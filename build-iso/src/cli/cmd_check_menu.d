build-iso/src/cli/cmd_check_menu.o: src/cli/cmd_check_menu.c \
 src/cli/../script/menu.h src/cli/../script/../core/err.h \
 src/cli/../script/key.h src/cli/../script/optable.h \
 src/cli/../script/menu.h src/cli/cli.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/err.h src/cli/../core/vol.h \
 src/cli/../core/mat.h src/cli/../io/vio.h src/cli/../io/../core/err.h \
 src/cli/../io/../core/img.h src/cli/../io/../core/vol.h \
 src/cli/../io/raw.h
src/cli/../script/menu.h:
src/cli/../script/../core/err.h:
src/cli/../script/key.h:
src/cli/../script/optable.h:
src/cli/../script/menu.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/err.h:
src/cli/../core/vol.h:
src/cli/../core/mat.h:
src/cli/../io/vio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:

build-iso/tests/t_menu.o: tests/t_menu.c src/core/alloc.h src/core/err.h \
 src/io/rfile.h src/io/../core/err.h src/script/menu.h \
 src/script/../core/err.h src/script/key.h src/script/optable.h \
 src/script/menu.h tests/t.h
src/core/alloc.h:
src/core/err.h:
src/io/rfile.h:
src/io/../core/err.h:
src/script/menu.h:
src/script/../core/err.h:
src/script/key.h:
src/script/optable.h:
src/script/menu.h:
tests/t.h:

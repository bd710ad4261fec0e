build-iso/src/script/menu.o: src/script/menu.c src/script/menu.h \
 src/script/../core/err.h src/script/key.h src/script/../core/alloc.h \
 src/script/../core/err.h src/script/../io/rfile.h \
 src/script/../io/../core/err.h
src/script/menu.h:
src/script/../core/err.h:
src/script/key.h:
src/script/../core/alloc.h:
src/script/../core/err.h:
src/script/../io/rfile.h:
src/script/../io/../core/err.h:

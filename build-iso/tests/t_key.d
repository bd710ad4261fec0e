build-iso/tests/t_key.o: tests/t_key.c src/script/key.h \
 src/script/../core/err.h tests/t.h
src/script/key.h:
src/script/../core/err.h:
tests/t.h:

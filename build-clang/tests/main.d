build-clang/tests/main.o: tests/main.c tests/t.h \
  build-clang/tests/groups.inc

tests/t.h:

build-clang/tests/groups.inc:

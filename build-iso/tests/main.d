build-iso/tests/main.o: tests/main.c tests/t.h build-iso/tests/groups.inc
tests/t.h:
build-iso/tests/groups.inc:

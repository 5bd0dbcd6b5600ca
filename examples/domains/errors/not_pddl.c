#include <stdio.h>

/* Not PDDL at all: a C program. */
int main(void) {
  printf("hello (world)\n");
  return 0;
}

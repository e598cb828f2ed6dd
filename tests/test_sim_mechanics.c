#include "test_support.h"
static void none(void**s){(void)s;}
int main(void){const struct CMUnitTest t[]={cmocka_unit_test(none)};return cmocka_run_group_tests(t,NULL,NULL);}

#include "app/app.h"

int main(int argc, char** argv) { return wingbeat::app::run(argc, argv); }

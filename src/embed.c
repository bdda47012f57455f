/* embed — build tool: turn a text file into a C string constant.
 * usage: embed SYMBOL INPUT OUTPUT.c */
#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: embed SYMBOL INPUT OUTPUT.c\n");
        return 2;
    }
    FILE *in = fopen(argv[2], "rb");
    FILE *out = fopen(argv[3], "w");
    if (!in || !out) {
        perror("embed");
        return 1;
    }
    fprintf(out, "/* generated from %s by embed; do not edit */\n", argv[2]);
    fprintf(out, "const char %s[] = {\n", argv[1]);
    int c, col = 0;
    while ((c = fgetc(in)) != EOF) {
        fprintf(out, "%d,", c > 127 ? c - 256 : c); /* plain char may be signed */
        if (++col == 24) {
            fputc('\n', out);
            col = 0;
        }
    }
    fprintf(out, "0};\n");
    fclose(in);
    return fclose(out) == 0 ? 0 : 1;
}

/* A strict RFC 4180 reader, for the tests that check the bench's CSV files: records end with LF
 * or CRLF, fields are separated by commas, a field is either plain (no quote, comma or line
 * break in it) or quoted ("...", a quote inside written twice, nothing after the closing quote
 * but a comma or the end of the record). Anything else is an error with its line. */
#ifndef CH_CSV_RFC4180_H
#define CH_CSV_RFC4180_H

#include <stdio.h>
#include <string.h>

#define CSV_MAX_FIELDS 64
#define CSV_MAX_TEXT 4096

typedef struct csv_record {
    int n;                         /* fields */
    char *field[CSV_MAX_FIELDS];   /* each NUL-terminated, pointing into text */
    char text[CSV_MAX_TEXT];
} csv_record;

/* Reads the next record of f into r. Returns 1 for a record, 0 at the end of the file, -1 on a
 * malformed record (why in err, with the line; *line counts the lines read so far). */
static inline int csv_read(FILE *f, csv_record *r, int *line, char *err, size_t len)
{
    int c = fgetc(f), used = 0;
    if (c == EOF)
        return 0;
    r->n = 0;
    int start_line = ++*line;
    for (;;) {
        if (r->n == CSV_MAX_FIELDS || used >= CSV_MAX_TEXT - 1) {
            snprintf(err, len, "line %d: record too large", start_line);
            return -1;
        }
        r->field[r->n++] = r->text + used;
        if (c == '"') {
            for (;;) {
                c = fgetc(f);
                if (c == EOF) {
                    snprintf(err, len, "line %d: quoted field not closed", start_line);
                    return -1;
                }
                if (c == '"') {
                    c = fgetc(f);
                    if (c != '"')
                        break; /* the closing quote */
                }
                if (c == '\n')
                    ++*line;
                if (used >= CSV_MAX_TEXT - 1) {
                    snprintf(err, len, "line %d: record too large", start_line);
                    return -1;
                }
                r->text[used++] = (char)c;
            }
            if (c != ',' && c != '\n' && c != '\r' && c != EOF) {
                snprintf(err, len, "line %d: '%c' after a closing quote", *line, c);
                return -1;
            }
        } else {
            while (c != ',' && c != '\n' && c != '\r' && c != EOF) {
                if (c == '"') {
                    snprintf(err, len, "line %d: quote inside an unquoted field", *line);
                    return -1;
                }
                if (used >= CSV_MAX_TEXT - 1) {
                    snprintf(err, len, "line %d: record too large", start_line);
                    return -1;
                }
                r->text[used++] = (char)c;
                c = fgetc(f);
            }
        }
        r->text[used++] = '\0';
        if (c == ',') {
            c = fgetc(f);
            continue;
        }
        if (c == '\r' && (c = fgetc(f)) != '\n') {
            snprintf(err, len, "line %d: carriage return without line feed", *line);
            return -1;
        }
        return 1; /* LF, CRLF or the end of the file */
    }
}

#endif

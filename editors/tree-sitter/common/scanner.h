// The lexical rules of skel's three languages, for their tree-sitter grammars.
//
// skel's one lexer is crates/skel-syntax/src/lexer/ (and token.rs); this is its rules in C, so that a
// tree-sitter tree and the LALRPOP parse agree on every file (the agreement test in
// crates/skel-tree-sitter checks it). Every word, comment and bad character is scanned here,
// never by tree-sitter's generated lexer, for two reasons:
//
// - A word is a maximal run of letters, digits, `_`, `.`, `+` and `-`, classified whole
//   (`4x` and `a-b` are one malformed word). The generated lexer is context-aware: where only
//   a name may follow, it would read `a-b` as the name `a` and go on. Scanning whole words
//   here, whatever the parse state, keeps the token stream exactly skel's.
// - A name followed by `:` (white space and comments may come between) is a label, as in
//   skel's lexer; that needs a look-ahead past comments.
//
// Letters, digits and white space beyond ASCII are Rust's `char::is_alphabetic`,
// `is_numeric` and `is_whitespace`, from the tables in unicode.h, which a test writes from
// Rust itself.
//
// The scanner keeps no state between tokens and uses no C library function, so it builds
// for WebAssembly (Zed) as it is.

#ifndef SKEL_TREE_SITTER_SCANNER_H
#define SKEL_TREE_SITTER_SCANNER_H

#include "tree_sitter/parser.h"
#include "unicode.h"

static inline bool skel_in_ranges(const int32_t ranges[][2], uint32_t count, int32_t c) {
  uint32_t low = 0, high = count;
  while (low < high) {
    uint32_t mid = low + (high - low) / 2;
    if (c < ranges[mid][0]) {
      high = mid;
    } else if (c > ranges[mid][1]) {
      low = mid + 1;
    } else {
      return true;
    }
  }
  return false;
}

#define SKEL_COUNT(table) ((uint32_t)(sizeof(table) / sizeof(table[0])))

static inline bool skel_is_space(int32_t c) {
  return skel_in_ranges(skel_white_space, SKEL_COUNT(skel_white_space), c);
}

static inline bool skel_is_alphabetic(int32_t c) {
  return skel_in_ranges(skel_alphabetic, SKEL_COUNT(skel_alphabetic), c);
}

static inline bool skel_is_alphanumeric(int32_t c) {
  return skel_is_alphabetic(c) || skel_in_ranges(skel_numeric, SKEL_COUNT(skel_numeric), c);
}

static inline bool skel_is_ascii_digit(int32_t c) { return c >= '0' && c <= '9'; }

// A character of a word: an ASCII letter, digit, `_`, `.`, `+` or `-`, or a non-ASCII letter
// or digit.
static inline bool skel_is_word_char(int32_t c) {
  if (c < 0x80) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || skel_is_ascii_digit(c) ||
           c == '_' || c == '.' || c == '+' || c == '-';
  }
  return skel_is_alphanumeric(c);
}

typedef enum {
  SKEL_WORD_NAME,
  SKEL_WORD_NUMBER,
  SKEL_WORD_BAD,
} SkelWordKind;

// The longest keyword of any of the languages (`together`), and one more byte to tell a
// longer word from it.
#define SKEL_KEYWORD_MAX 9

// A word as scanned: its kind, and its first bytes for comparing with keywords.
typedef struct {
  SkelWordKind kind;
  char text[SKEL_KEYWORD_MAX];
  uint32_t length; // in characters
  bool ascii;
} SkelWord;

// Whether `word` is exactly `keyword` (an ASCII string).
static inline bool skel_word_is(const SkelWord *word, const char *keyword) {
  if (!word->ascii) {
    return false;
  }
  uint32_t i = 0;
  for (; keyword[i] != 0; i++) {
    if (i >= word->length || i >= SKEL_KEYWORD_MAX || word->text[i] != keyword[i]) {
      return false;
    }
  }
  return i == word->length;
}

// Follows skel's number rule, `[+-]?(digits(.digits*)?|.digits)`, a character at a time.
typedef struct {
  bool ok;    // no character so far breaks the rule
  bool digit; // a digit was seen
  bool dot;   // the `.` was seen
} SkelNumber;

static inline void skel_number_step(SkelNumber *number, int32_t c, bool first) {
  if (skel_is_ascii_digit(c)) {
    number->digit = true;
  } else if (c == '.' && !number->dot) {
    number->dot = true;
  } else if (!(first && (c == '+' || c == '-'))) {
    number->ok = false;
  }
}

// Scans the word at the lexer's position (a word character) to its end, and classifies it as
// skel's lexer does: a number is ASCII and follows the number rule; a name is a letter or `_`
// and then letters, digits and `_`; anything else is a malformed word.
static inline void skel_scan_word(TSLexer *lexer, SkelWord *word) {
  SkelNumber number = {true, false, false};
  bool name = true;
  word->length = 0;
  word->ascii = true;
  while (!lexer->eof(lexer) && skel_is_word_char(lexer->lookahead)) {
    int32_t c = lexer->lookahead;
    bool first = word->length == 0;
    if (c >= 0x80) {
      word->ascii = false;
    }
    if (first) {
      name = c == '_' || skel_is_alphabetic(c);
    } else if (!(c == '_' || skel_is_alphanumeric(c))) {
      name = false;
    }
    skel_number_step(&number, c, first);
    if (word->length < SKEL_KEYWORD_MAX) {
      word->text[word->length] = (char)(c < 0x80 ? c : 0);
    }
    word->length++;
    lexer->advance(lexer, false);
  }
  lexer->mark_end(lexer);
  if (word->ascii && number.ok && number.digit) {
    word->kind = SKEL_WORD_NUMBER;
  } else if (name) {
    word->kind = SKEL_WORD_NAME;
  } else {
    word->kind = SKEL_WORD_BAD;
  }
}

// Moves past white space; a line feed too unless `newline_is_token` (movement scripts).
// Before a token the white space is skipped (`skip`: not part of the token); in a look-ahead
// past a token's end it must not be, which would move the token's start.
static inline void skel_skip_space(TSLexer *lexer, bool newline_is_token, bool skip) {
  while (!lexer->eof(lexer) && skel_is_space(lexer->lookahead)) {
    if (newline_is_token && lexer->lookahead == '\n') {
      return;
    }
    lexer->advance(lexer, skip);
  }
}

// After a `/*`: moves past the comment's `*/`, or to the end of the file. Returns whether
// the comment was closed. Comments do not nest: the first `*/` ends one.
static inline bool skel_finish_comment(TSLexer *lexer, bool skip) {
  bool star = false;
  while (!lexer->eof(lexer)) {
    int32_t c = lexer->lookahead;
    lexer->advance(lexer, skip);
    if (star && c == '/') {
      return true;
    }
    star = c == '*';
  }
  return false;
}

// Whether a `:` follows, past white space (line feeds included) and comments: the look-ahead
// that makes a name a label. It moves the lexer, so it comes after the token's `mark_end`.
static inline bool skel_colon_follows(TSLexer *lexer) {
  for (;;) {
    skel_skip_space(lexer, false, false);
    if (lexer->eof(lexer) || lexer->lookahead != '/') {
      break;
    }
    lexer->advance(lexer, false);
    if (lexer->lookahead != '*') {
      return false;
    }
    lexer->advance(lexer, false);
    if (!skel_finish_comment(lexer, false)) {
      return false;
    }
  }
  return !lexer->eof(lexer) && lexer->lookahead == ':';
}

// What the lexer found at a token's start, once white space is skipped.
typedef enum {
  SKEL_FOUND_NOTHING,     // the end of the file, or a character the grammar lexes itself
  SKEL_FOUND_WORD,        // a word, scanned into the `SkelWord`
  SKEL_FOUND_COMMENT,     // a closed comment
  SKEL_FOUND_UNTERMINATED, // a comment that runs to the end of the file
  SKEL_FOUND_BAD_CHAR,    // one character that starts no token
} SkelFound;

// The token at the lexer's position, after white space: a word, a comment or a bad
// character. `(`, `)`, `:`, `;` and (when `newline_is_token`) a line feed are left to the
// grammar's own lexer.
static inline SkelFound skel_scan_token(TSLexer *lexer, SkelWord *word, bool newline_is_token) {
  skel_skip_space(lexer, newline_is_token, true);
  if (lexer->eof(lexer)) {
    return SKEL_FOUND_NOTHING;
  }
  int32_t c = lexer->lookahead;
  if (c == '(' || c == ')' || c == ':' || c == ';' || (newline_is_token && c == '\n')) {
    return SKEL_FOUND_NOTHING;
  }
  if (skel_is_word_char(c)) {
    skel_scan_word(lexer, word);
    return SKEL_FOUND_WORD;
  }
  lexer->advance(lexer, false);
  if (c == '/' && !lexer->eof(lexer) && lexer->lookahead == '*') {
    lexer->advance(lexer, false);
    bool closed = skel_finish_comment(lexer, false);
    lexer->mark_end(lexer);
    return closed ? SKEL_FOUND_COMMENT : SKEL_FOUND_UNTERMINATED;
  }
  lexer->mark_end(lexer);
  return SKEL_FOUND_BAD_CHAR;
}

// The scanner has no state: these are the same for every language.
#define SKEL_STATELESS_SCANNER(language)                                                      \
  void *tree_sitter_##language##_external_scanner_create(void) { return NULL; }             \
  void tree_sitter_##language##_external_scanner_destroy(void *payload) { (void)payload; }  \
  unsigned tree_sitter_##language##_external_scanner_serialize(void *payload, char *buffer) { \
    (void)payload;                                                                          \
    (void)buffer;                                                                           \
    return 0;                                                                               \
  }                                                                                         \
  void tree_sitter_##language##_external_scanner_deserialize(void *payload, const char *buffer, \
                                                              unsigned length) {            \
    (void)payload;                                                                          \
    (void)buffer;                                                                           \
    (void)length;                                                                           \
  }

#endif

// The external scanner of the movement script language (.moves): words, keywords, comments
// and bad characters, by skel's lexer rules (../../common/scanner.h). Line feeds, which end
// statements, are left to the grammar's own lexer.

#include "../../common/scanner.h"

// The order of `externals` in grammar.js.
enum TokenType {
  NAME,
  NUMBER,
  INVALID,
  BEND,
  PIVOT,
  ABOUT,
  OVER,
  REPEAT,
  TOGETHER,
  FRAME,
  RESET,
  END,
  COMMENT,
  UNTERMINATED_COMMENT,
  STRAY,
};

// The keywords, in the order of their tokens from BEND: the words skel's token adapter
// reserves, and `begin`, which its lexer reserves.
static const char *const KEYWORDS[] = {
    "bend", "pivot", "about", "over", "repeat", "together", "frame", "reset", "end",
};

SKEL_STATELESS_SCANNER(skel_moves)

static enum TokenType name_token(const SkelWord *word) {
  for (unsigned i = 0; i < sizeof(KEYWORDS) / sizeof(KEYWORDS[0]); i++) {
    if (skel_word_is(word, KEYWORDS[i])) {
      return (enum TokenType)(BEND + i);
    }
  }
  return skel_word_is(word, "begin") ? STRAY : NAME;
}

// Every token is returned whatever the parse state expects, as skel's lexer does.
bool tree_sitter_skel_moves_external_scanner_scan(void *payload, TSLexer *lexer,
                                                  const bool *valid_symbols) {
  (void)payload;
  (void)valid_symbols;
  SkelWord word;
  switch (skel_scan_token(lexer, &word, true)) {
  case SKEL_FOUND_NOTHING:
    return false;
  case SKEL_FOUND_COMMENT:
    lexer->result_symbol = COMMENT;
    return true;
  case SKEL_FOUND_UNTERMINATED:
    lexer->result_symbol = UNTERMINATED_COMMENT;
    return true;
  case SKEL_FOUND_BAD_CHAR:
    lexer->result_symbol = INVALID;
    return true;
  case SKEL_FOUND_WORD:
    break;
  }
  switch (word.kind) {
  case SKEL_WORD_NUMBER:
    lexer->result_symbol = NUMBER;
    break;
  case SKEL_WORD_BAD:
    lexer->result_symbol = INVALID;
    break;
  case SKEL_WORD_NAME:
    lexer->result_symbol = name_token(&word);
    break;
  }
  return true;
}

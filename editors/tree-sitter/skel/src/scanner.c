// The external scanner of the skeleton language (.skel): words, labels, comments and bad
// characters, by skel's lexer rules (../../common/scanner.h).

#include "../../common/scanner.h"

// The order of `externals` in grammar.js.
enum TokenType {
  NAME,
  LABEL,
  NUMBER,
  INVALID,
  BEGIN,
  END,
  COMMENT,
  UNTERMINATED_COMMENT,
};

SKEL_STATELESS_SCANNER(skel)

// Every token is returned whatever the parse state expects, as skel's lexer does: a token
// the grammar does not allow there is a syntax error, as it is for LALRPOP.
bool tree_sitter_skel_external_scanner_scan(void *payload, TSLexer *lexer,
                                            const bool *valid_symbols) {
  (void)payload;
  (void)valid_symbols;
  SkelWord word;
  switch (skel_scan_token(lexer, &word, false)) {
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
    if (skel_word_is(&word, "begin")) {
      lexer->result_symbol = BEGIN;
    } else if (skel_word_is(&word, "end")) {
      lexer->result_symbol = END;
    } else {
      lexer->result_symbol = skel_colon_follows(lexer) ? LABEL : NAME;
    }
    break;
  }
  return true;
}

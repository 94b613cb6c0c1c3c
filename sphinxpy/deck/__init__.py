"""The input deck: syntax (lines, includes, blocks), the keyword table assembled from
the physics packages, and validation into typed values in internal units."""

from sphinxpy.errors import DeckError
from sphinxpy.deck.validate import parse_deck_text, read_deck
from sphinxpy.deck.validated import Deck, Statement

__all__ = ["Deck", "DeckError", "Statement", "parse_deck_text", "read_deck"]

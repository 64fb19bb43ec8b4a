# Words after which a command names its object (plugins/speech/understanding/refuse.py): a word no
# command of the domain uses right after one of these, or after a colour, is a thing that is
# not a cube ("hand me the scissors"), and the command is refused.
naming_words: [the, a, an, my, your, this, that, these, those, some, any]

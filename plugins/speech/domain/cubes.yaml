# The speech domain of WS1 (paper 5.7.4): what a user may say to the cube robot.
#
# This one file generates the NLU training sentences, the speech recogniser's JSGF grammar
# and n-gram language model, and its pronouncing dictionary, so the recogniser's vocabulary
# can never drift from what is understood.  Rebuild the NLU model after editing it:
#     rosa-engine speech train
#
# Template syntax (JSGF-like):
#   word word        a sequence          (a | b c)   alternatives
#   [optional]       may be left out     <rule>      a rule from `rules`
#   <role:rule>      a rule whose slots belong to the cube `role`: source, destination or
#                    relative (the cube a "next to" is about)
#   {slot}           a value of a slot from `slots`; its words are tagged with the slot
#
# Intents with an `operation` are cube commands: the entities are the paper's CubeAction
# form {source, destination} (5.3.3), each {letter, color, position}; `defaults` fill in what
# the sentence leaves implicit (picking puts the cube into the gripper, [0, 0, -1]).
domain: cubes
language: en-us

slots:
  letter: {letters: true}                # A-Z, spoken as letter names (see `letters`)
  color:
    values:
      black: [black, dark]
      white: [white, light]
  pointed_cube:                          # a cube the user points at: position "spot"
    position: spot
    phrases: [this one, that one, "this <cube>", "that <cube>", this, that, "this {color} <cube>",
              "that {color} <cube>", "this {color} one", "that {color} one",
              the one i am pointing at, "the <cube> i am pointing at", the one here, "the <cube> here",
              "(the one | the <cube>) i am <showing>", "(the one | the <cube>) (under | below) my finger",
              "(the one | the <cube>) my finger is (on | at)"]
  pointed_place:                         # a place the user points at: position "spot"
    position: spot
    phrases: [here, there, over here, over there, right here, right there, where i am pointing,
              where i point, "(on | onto | to | at | in) (this | that) (spot | position | place | field | square | location)",
              "where my finger is", "where i am <showing>", "(right | just) where i am <showing>",
              "wherever i point", "(to | at | on | in) the (spot | position | place | square) i am <showing>",
              "(to | at | on | in) the (spot | position | place | square) i (point to | point at | show you)"]
  held_cube:                             # the cube in the robot's gripper: [0, 0, -1]
    position: gripper
    phrases: [it, "the <cube> you are holding", "the <cube> in your hand",
              "the <cube> in your gripper", what you are holding, the one you are holding,
              "your <cube>", the one in your gripper, what you have, what you have got,
              "the <cube> you have [got]", "(what | the <cube>) you are carrying", "the one you have [got]",
              "the thing (in | inside) your (hand | gripper | claw)", "what is in your (hand | gripper)"]

# How letters are spoken.  The recogniser writes each letter as one capital; the NLU also
# reads these spellings in typed or injected text.
letters:
  A: [a, ay]
  B: [b, bee]
  C: [c, see, cee]
  D: [d, dee]
  E: [e]
  F: [f, ef]
  G: [g, gee]
  H: [h, aitch]
  I: [i, eye]
  J: [j, jay]
  K: [k, kay]
  L: [l, el]
  M: [m, em]
  N: [n, en]
  O: [o, oh]
  P: [p, pee]
  Q: [q, cue, queue]
  R: [r, are]
  S: [s, es]
  T: [t, tee]
  U: [u, you]
  V: [v, vee]
  W: [w]
  X: [x, ex]
  Y: [y, why]
  Z: [z, zee, zed]

# Pronunciations (CMU phones) for words the bundled dictionary lacks or says differently.
# Add the words of a new wake phrase here if `rosa-engine speech check` says they are missing.
pronunciations:
  rosa: [R OW Z AH]

rules:
  cube: [cube, block, square block, letter cube, box, brick, piece]
  polite: [please, could you, can you, would you, could you please, can you please,
           would you please, i want you to, i would like you to, now, okay, robot, i need you to,
           go and, go on and, just, kindly, "(could | can | would) you just", okay now, so]
  thanks: [please, thanks, thank you, for me, now, right now]
  desc:                                  # a cube described by letter and/or colour
    - "the {color} <cube> {letter}"
    - "the {color} {letter}"
    - "the {letter}"
    - "the <cube> {letter}"
    - "the {letter} <cube>"
    - "the {color} {letter} <cube>"
    - "the <cube> with the letter {letter}"
    - "the {color} <cube> with the letter {letter}"
    - "the {color} <cube> with (a | an) {letter}"
    - "the <cube> with (a | an) {letter} on it"
    - "the {color} <cube> (that says | showing | marked) {letter}"
    - "the [{color}] <cube> (labelled | labeled | with the letter | marked with) {letter}"
    - "the [{color}] <cube> (with | that has) (a | an | the) {letter} on it"
    - "the letter {letter}"
    - "(a | the | one) {color} <cube>"
    - "the {color} one"
    - "letter {letter}"
    - "{letter}"
  pointed: ["{pointed_cube}"]            # a cube on the table the user points at
  target:                                # where a cube goes, relative to another or pointed at
    - "(on top of | on | onto | upon | on to) <destination:desc>"
    - "(next to | beside | by | alongside | right next to) <relative:desc>"
  to_spot: ["{pointed_place}"]
  held: ["{held_cube}", "the <cube>"]
  user_from: [from me, from my hand, out of my hand, off me, off my hands, out of my fingers,
              from my fingers]
  user_cube: ["the <cube> i am holding", the one i am holding, "the <cube> in my hand",
              "my <cube>", what i am holding, "the <cube> from my hand", what is in my hand,
              "the one in my hand", "the <cube> i am (giving | handing | passing) you",
              "what i am (giving | handing | passing) you"]
  to_user: ["to me", "over to me", "to my hand", "into my hand", "back to me", "in my hand",
            "my way", "over here to me", "back"]
  showing: [pointing at, pointing to, showing you, showing, indicating, touching]
  pick_verb: [pick up, lift, lift up, grab, grasp, take, get, fetch, pick, hold, grip, raise,
              take hold of, get hold of, grab hold of, collect, picking up, lifting, grabbing]
  put_verb: [put, place, set, move, drop, lay, stack, put down, set down, position, lower, release,
             let go of, pile, lay down, putting, placing, setting]
  move_verb: [move, shift, slide, carry, relocate, transfer, bring, moving, shifting]
  give_verb: [give, hand, pass, bring, hand over, pass over, giving, handing, passing]
  want: [i want, i would like, i need, i would love, i wish]
  moved: [put, placed, moved, stacked, set, put down]
  goes: [goes, should go, can go, must go, belongs, needs to go]

operations:                              # the paper's 4 basic and 3 complex operations (5.3.3)
  pick: {source: table, destination: gripper}
  take: {source: user, destination: gripper}
  place: {source: gripper, destination: table}
  give: {source: gripper, destination: user}
  pick_place: {source: table, destination: table}
  take_place: {source: user, destination: table}
  pick_give: {source: table, destination: user}

intents:
  # -- the 14 cube operations (5.7.4): 7 by speech alone, 7 with a pointing gesture -----
  pick:
    operation: pick
    templates:
      - "[<polite>] <pick_verb> <source:desc> [up] [<thanks>]"
      - "[<polite>] pick <source:desc> up [<thanks>]"
      - "i (want | need) <source:desc> in your gripper"
      - "[<polite>] grab <source:desc> from the table"
      - "[<polite>] <pick_verb> <source:desc> (off | from) the table [<thanks>]"
      - "<source:desc> [<polite>] (pick | lift) it up [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and hold (it | onto it) [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> (into the air | up high)"
      - "would you mind (picking up | lifting | grabbing) <source:desc> [<thanks>]"
  pick_spot:
    operation: pick
    pointing: source
    templates:
      - "[<polite>] <pick_verb> <source:pointed> [up] [<thanks>]"
      - "[<polite>] pick <source:pointed> up [<thanks>]"
      - "<source:pointed> [<polite>] (pick | lift) it up [<thanks>]"
      - "would you mind (picking up | lifting | grabbing) <source:pointed> [<thanks>]"
  take:
    operation: take
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> [<thanks>]"
      - "[<polite>] take <source:user_cube> [<thanks>]"
      - "[<polite>] (grab | get | take) <source:user_cube> from me"
      - "here (take it | take this | you go take it)"
      - "[<polite>] (take | receive) the <cube> i am giving you"
      - "[here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (take | grab) it"
      - "here you (go | are) [please] take (it | this | this <cube>) [<source:user_from>]"
      - "[<polite>] (accept | receive) <source:user_cube> [<thanks>]"
      - "[<polite>] take this off my hands [<thanks>]"
      - "here is a <cube> [please] take it"
  place:
    operation: place
    templates:
      - "[<polite>] <put_verb> <source:held> <target> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <target> [<thanks>]"
      - "[<polite>] (put down | set down | drop | lower | release) <target> [<thanks>]"
      - "[<polite>] (let go of | release) <source:held> <target> [<thanks>]"
  place_spot:
    operation: place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:held> <destination:to_spot> [<thanks>]"
      - "[<polite>] (put | set) <source:held> down <destination:to_spot> [<thanks>]"
      - "[<polite>] (drop | place | put) <source:held> <destination:to_spot>"
      - "[<polite>] (put down | set down | drop | lower | release) <destination:to_spot> [<thanks>]"
      - "[<polite>] (let go of | release) <source:held> <destination:to_spot> [<thanks>]"
  give:
    operation: give
    templates:
      - "[<polite>] <give_verb> me <source:held> [<thanks>]"
      - "[<polite>] <give_verb> <source:held> <to_user> [<thanks>]"
      - "[<polite>] hand <source:held> over [<thanks>]"
      - "[<polite>] give me the <cube> [<thanks>]"   # ambiguous (5.7.4): held or pointed at
      - "i (want | would like) <source:held> back"
      - "[<polite>] let me have <source:held> [<thanks>]"
      - "(can | could | may) i (have | get) <source:held> [back] [please]"
      - "<want> to have <source:held> [back]"
      - "[<polite>] (release | drop) <source:held> into my hand"
  pick_give:
    operation: pick_give
    templates:
      - "[<polite>] <give_verb> me <source:desc> [<thanks>]"
      - "[<polite>] <give_verb> <source:desc> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass | bring) it <to_user>"
      - "[<polite>] <pick_verb> <source:desc> and (give | hand | pass) me it"
      - "(can | could | may) i (have | get) <source:desc> [please]"
      - "i (want | need | would like) <source:desc> [please]"
      - "[<polite>] let me have <source:desc> [<thanks>]"
      - "<want> to (have | hold) <source:desc> [please]"
      - "[<polite>] (fetch | get | bring) me <source:desc> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | drop) it <to_user> [<thanks>]"
  pick_give_spot:
    operation: pick_give
    pointing: source
    templates:
      - "[<polite>] <give_verb> me <source:pointed> [<thanks>]"
      - "[<polite>] <give_verb> <source:pointed> <to_user> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (give | hand | pass | bring) it <to_user>"
      - "(can | could | may) i (have | get) <source:pointed> [please]"
      - "i (want | need | would like) <source:pointed> [please]"
      - "[<polite>] let me have <source:pointed> [<thanks>]"
      - "<want> to (have | hold) <source:pointed> [please]"
      - "[<polite>] (fetch | get | bring) me <source:pointed> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | drop) it <to_user> [<thanks>]"
  pick_place:
    operation: pick_place
    templates:
      - "[<polite>] <put_verb> <source:desc> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <move_verb> <source:desc> [over | across] <target> [<thanks>]"
      - "<want> <source:desc> <moved> <target> [please]"
      - "<source:desc> <goes> <target>"
      - "[<polite>] <move_verb> <source:desc> so (it is | it sits | that it is) <target>"
  pick_place_to_spot:
    operation: pick_place
    pointing: destination
    templates:
      - "[<polite>] <put_verb> <source:desc> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:desc> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <move_verb> <source:desc> [over] <destination:to_spot> [<thanks>]"
      - "<want> <source:desc> <moved> <destination:to_spot> [please]"
      - "<source:desc> <goes> <destination:to_spot>"
      - "[<polite>] <pick_verb> <source:desc> and leave it <destination:to_spot>"
  pick_place_from_spot:
    operation: pick_place
    pointing: source
    templates:
      - "[<polite>] <put_verb> <source:pointed> <target> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <move_verb> <source:pointed> [over | across] <target> [<thanks>]"
      - "<want> <source:pointed> <moved> <target> [please]"
      - "<source:pointed> <goes> <target>"
      - "[<polite>] <move_verb> <source:pointed> so (it is | it sits | that it is) <target>"
  pick_place_spots:
    operation: pick_place
    pointing: both
    templates:
      - "[<polite>] <put_verb> <source:pointed> <destination:to_spot> [<thanks>]"
      - "[<polite>] <pick_verb> <source:pointed> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <move_verb> <source:pointed> [over] <destination:to_spot> [<thanks>]"
      - "<want> <source:pointed> <moved> <destination:to_spot> [please]"
      - "<source:pointed> <goes> <destination:to_spot>"
  take_place:
    operation: take_place
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | stack) it <target> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <target> [<thanks>]"
      - "[here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (put | place | set | stack) it <target>"
      - "here is a <cube> [please] (put | place | set | stack) it <target>"
      - "here [you go] take (it | this) and (put | place | set | stack) it <target>"
      - "<source:user_cube> <goes> <target>"
  take_place_spot:
    operation: take_place
    pointing: destination
    templates:
      - "[<polite>] take (it | this | the <cube> | this <cube>) <source:user_from> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] take <source:user_cube> and (put | place | set | drop) it <destination:to_spot> [<thanks>]"
      - "[<polite>] <put_verb> <source:user_cube> <destination:to_spot> [<thanks>]"
      - "[here] i am (handing | giving | passing) you (a | this | the | my) <cube> [please] (put | place | set | drop) it <destination:to_spot>"
      - "here is a <cube> [please] (put | place | set | drop) it <destination:to_spot>"
      - "here [you go] take (it | this) and (put | place | set | drop) it <destination:to_spot>"
      - "<source:user_cube> <goes> <destination:to_spot>"

  # -- dialogue ------------------------------------------------------------------------
  yes:
    templates: ["yes", "yeah", "yep", "yes please", "sure", "correct", "right", "exactly",
                "that is right", "that is correct", "yes that one", "yes do it", "go ahead",
                "do it", "okay", "okay do it", "affirmative", "of course", "yes exactly",
                "yes that is right", "that is the one", "please do", "absolutely", "fine",
                "yup", "sure thing", "definitely", "go for it", "yes go for it", "sounds good",
                "that sounds good", "that is what i meant", "yes that is what i meant", "all right",
                "alright", "perfect", "yes indeed", "certainly"]
  no:
    templates: ["no", "nope", "no thanks", "no thank you", "wrong", "that is wrong",
                "not that one", "no not that one", "that is not right", "incorrect",
                "no the other one", "negative", "not really", "no it is not", "nah",
                "no that is wrong", "no i did not say that", "not at all", "no way", "definitely not",
                "that is not what i meant", "no that is not what i meant", "not the one i wanted",
                "that is not the one", "no no", "wrong one", "not quite"]
  stop:
    templates: ["stop", "stop it", "stop now", "halt", "freeze", "stop the robot",
                "stop moving", "wait stop", "emergency stop", "hold on", "stop right there",
                "stop stop", "do not move", "pause", "stop everything", "whoa", "whoa stop",
                "hold it", "do not move any further", "stop immediately", "wait"]
  cancel:
    templates: ["cancel", "cancel that", "cancel it", "never mind", "forget it", "abort",
                "forget that", "cancel the command", "do not do that", "skip it",
                "leave it", "nothing", "cancel please", "scratch that", "undo that", "call it off",
                "forget about that", "forget what i said", "i changed my mind",
                "i have changed my mind", "do not bother", "drop it", "never mind that"]
  repeat:
    templates: ["repeat", "repeat that", "repeat please", "say that again", "what did you say",
                "pardon", "pardon me", "sorry what", "come again", "could you repeat that",
                "please repeat", "say it again", "what was that", "i did not understand you",
                "can you say that again", "once more", "one more time", "say it once more",
                "say that one more time", "i missed that", "sorry i missed that", "what was that again",
                "again please", "i did not hear you", "i did not catch that"]
  help:
    templates: ["help", "help me", "i need help", "what can i say", "what can you do",
                "how does this work", "what do i do now", "show me the commands",
                "what are the commands", "how do i use this", "please help", "i am lost",
                "how do i move a <cube>", "explain how this works", "what should i say",
                "what commands do you understand", "i do not know what to say", "give me some help",
                "can you help me", "how do i talk to you", "what am i supposed to say",
                "i do not understand", "what do you understand"]
  greet:
    templates: ["hello", "hi", "hey", "hello there", "hi there", "good morning", "good afternoon",
                "good evening", "hello robot", "hi robot", "nice to meet you", "greetings",
                "howdy", "good day", "hey there", "how are you", "how are you doing",
                "good to see you", "nice to see you", "hi how are you",
                "good morning to you", "morning"]
  logout:
    templates: ["log out", "log me out", "sign out", "sign me out", "logout", "goodbye",
                "bye", "bye bye", "see you", "see you later", "i am done", "i am finished",
                "that is all", "i am leaving", "end the session", "we are done", "good bye",
                "that is it for today", "thanks bye", "bye for now", "sign off", "end my session",
                "i have to go", "time to go", "i am done for today", "goodbye robot",
                "that is all for today", "please log me out"]

  # -- out of domain: trains the understanding to say `unknown` ------------------------
  unknown:
    unknown: true
    templates:
      - "what is the weather like today"
      - "i had pasta for lunch"
      - "the meeting starts at three"
      - "did you see the game last night"
      - "my phone is almost out of battery"
      - "where did i leave my keys"
      - "this coffee is really hot"
      - "we should paint the wall blue"
      - "the train was late again"
      - "i think it is going to rain"
      - "can you tell me a joke"
      - "what time is it"
      - "turn on the lights"
      - "play some music"
      - "call my mother"
      - "how old are you"
      - "open the window"
      - "i like the colour green"
      - "the printer is broken"
      - "let us have a coffee break"
      - "who won the election"
      - "send an email to my boss"
      - "the cat is sleeping on the sofa"
      - "my name is peter"
      - "how far is the station"
      - "the soup needs more salt"
      - "i forgot my password"
      - "we need more paper"
      - "is this seat taken"
      - "the car will not start"
      - "um"
      - "uh"
      - "hmm"
      - "oh"
      - "the"
      - "and then"
      - "so anyway"
      - "well you know"
      - "i mean"
      - "let me think"

# The phrases that wake the assistant (plugin config `wake.phrase` picks one).
wake_phrases: [hey rosa, okay rosa, hello rosa, hey robot]

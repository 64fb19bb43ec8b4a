statechart: session
description: >
  The Active Session of RoSA (paper 5.8, Figure 16): idle until someone is attentive,
  identify them by face, sign them in, then take commands until attention is lost.
initial: idle
states:
  idle:
    enter:
      - set: {user: null, user_name: "", intent_pending: null}
      - screen: {text: "Step up to the table to start"}
    on:
      attention:
        target: identifying
        guard: "event.attentive"
        actions:
          - set: {last_attentive: "=now"}

  identifying:
    description: attentive, but no identity yet
    enter:
      - screen: {text: "Authentication running", icons: [camera]}
    after:
      8s: unknown_person
    on:
      attention:
        guard: "event.attentive"
        actions:
          - set: {last_attentive: "=now"}
      attention_lost: idle
      face:
        - target: signed_in
          guard: "event.identity >= 0"
          actions:
            - set: {user: "=event.identity", user_name: "=event.name"}
            - say: "=\"Hello \" + event.name"

  unknown_person:
    enter:
      - say: "I do not know you yet. Please register at workstation 2."
      - screen: {text: "Please register at workstation 2"}
    after:
      6s: idle

  signed_in:
    tree: commands
    enter:
      - screen: {text: "=\"Signed in: \" + user_name", user: "=user_name"}
    exit:
      - say: "=\"Goodbye \" + user_name"
    on:
      attention:
        guard: "event.attentive"
        actions:
          - set: {last_attentive: "=now"}
      attention_lost: idle
    initial: ready
    states:
      ready:
        on:
          wake_word:
            target: listening
      listening:
        enter:
          - screen: {text: "Listening", icons: [listening], user: "=user_name"}
        after:
          6s: ready
        on:
          utterance:
            - guard: "not event.final"
              actions:
                - screen: {text: "Listening", icons: [listening], transcript: "=event.text",
                           user: "=user_name"}
          intent:
            target: understood
            actions:
              - set: {intent_pending: "=event"}
      understood:
        on:
          command_sent: executing
          command_refused: ready
      executing:
        description: the cube logic checks the command, then the robot moves
        on:
          cube_refused:
            target: ready
            actions:
              - say: "=event.reason"
          robot_state:
            - target: ready
              guard: "event.state == 'ready' and len(event.queue) == 0 and event.current == null"
            - target: ready
              guard: "event.state == 'error'"
              actions:
                - say: "=\"Sorry, \" + event.message"

statechart: safety
description: >
  Safety beats authorisation: "stop" from anyone in view aborts the robot at once, in every
  state of the session, signed in or not, and the log says who stopped it. Everything else
  stays with the signed-in user (the session chart). This chart runs beside the session so
  that no state of the session can forget it.
initial: watching
states:
  watching:
    on:
      intent:
        guard: "event.name == 'stop'"
        actions:
          - publish: {topic: robot_action, message: {mode: abort}}
          - log: "=\"robot stopped by \" + who_said(event)"
          - say: "Stopping."

<?xml version="1.0" encoding="UTF-8" ?>
<act><bml>
  <speech type="application/ssml+xml" id="s">
    She says
    "<mark name="well"/>well,<break time="600ms"/>
    for <mark name="money"/>$800,<break time="400ms"/>
    <mark name="okay"/>okay!"
  </speech>
  
  <sbm:animation name="LHandOnHip_RArm_GestureOffer" stroke="s:money"/>
  
  <gaze target="elder" start="s:well"/>
  
  <head type="NOD" amount="0.3" repeats="0.5" stroke="s:okay"/>
</bml></act>
<bml id="bml1" characterId="COUCH_M_1" xmlns="http://www.bml-initiative.org/bml/bml-1.0" 
  xmlns:bmlt="http://hmi.ewi.utwente.nl/bmlt">
  <speech id="s1" start="0">
    <text>Hello there. I am very important<sync id="important"/> and I want to talk.</text>
<description priority="2" type="offline">

<offline xmlns="http://www.yamaha.co.jp/vocaloid/schema/vsq3/">
1690,180,high,h aI
2050,300,ken-,kh e
2350,120,/,- n
</offline>

</description>
</speech>
</bml>

<?xml version="1.0" encoding="ISO-8859-1" ?>
<fml-apml>

	<bml>
            
            <head id="head1" start="0.0" end="0.5" lexeme="Aside_Left" />
            
	</bml>

	<fml>
	</fml>

</fml-apml>

<robotmodel/>
